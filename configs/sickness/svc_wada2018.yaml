# 6-DOF subjective-vertical-conflict model, parameter set of Wada, Fujisawa & Doi (2018), "Analysis of driver's
# head tilt using a mathematical model of motion sickness", Int. J. Ind. Ergon. 63:89-97, as the commented-out
# block of setSVCIN1Param.m in wachan459/6DoF-SVC_model-IN1_Vestibular (MIT licence); it runs in the IN1 equations.
# Spec: shared/spec/iso2631_and_sickness_models.md §4.1.b. K_wc: the source writes 5 with a comment "10"; 5 is the value.
name: Wada, Fujisawa & Doi 2018
k_a: {value: 0.1, unit: "-", tag: verified, source: "setSVCIN1Param.m, commented 2018 block (Ka)"}
k_omega: {value: 0.8, unit: "-", tag: verified, source: "setSVCIN1Param.m, commented 2018 block (Kw)"}
k_omega_c: {value: 5.0, unit: "-", tag: verified, source: "setSVCIN1Param.m, commented 2018 block (Kwc = 5, comment says 10)"}
k_vc: {value: 5.0, unit: 1/s, tag: verified, source: "setSVCIN1Param.m, commented 2018 block (Kvc)"}
k_ac: {value: 1.0, unit: "-", tag: verified, source: "setSVCIN1Param.m, commented 2018 block (Kac)"}
tau_d: {value: 7.0, unit: s, tag: verified, source: "setSVCIN1Param.m, commented 2018 block (taud)"}
tau_a: {value: 190.0, unit: s, tag: verified, source: "setSVCIN1Param.m, commented 2018 block (taua)"}
tau: {value: 5.0, unit: s, tag: verified, source: "setSVCIN1Param.m, commented 2018 block (tau)"}
b: {value: 0.5, unit: m/s^2, tag: verified, source: "setSVCIN1Param.m, commented 2018 block (b)"}
tau_i: {value: 720.0, unit: s, tag: verified, source: "setSVCIN1Param.m, commented 2018 block (tauI = 12*60)"}
p: {value: 85.0, unit: "%", tag: verified, source: "setSVCIN1Param.m, commented 2018 block (P)"}
gravity: {value: 9.81, unit: m/s^2, tag: verified, source: "sixdofSVC_IN1_public.m (|g| renormalised to 9.81)"}
