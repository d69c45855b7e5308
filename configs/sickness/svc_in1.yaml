# 6-DOF subjective-vertical-conflict model, parameter set "IN1" (Inoue, Liu & Wada 2023, SAE 2023-01-0176),
# as the active values of setSVCIN1Param.m in wachan459/6DoF-SVC_model-IN1_Vestibular (MIT licence).
# Spec: shared/spec/iso2631_and_sickness_models.md §4.1.b. K_a: a comment in the source says it was
# "provisionally set to 0 in Jan 2024" but the value left in the code is 0.1; the test vector of §4.1.d uses 0.1.
name: IN1 (Inoue, Liu & Wada 2023)
k_a: {value: 0.1, unit: "-", tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (Ka)"}
k_omega: {value: 0.1, unit: "-", tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (Kw)"}
k_omega_c: {value: 10.0, unit: "-", tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (Kwc)"}
k_vc: {value: 5.0, unit: 1/s, tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (Kvc)"}
k_ac: {value: 0.5, unit: "-", tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (Kac)"}
tau_d: {value: 7.0, unit: s, tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (taud)"}
tau_a: {value: 190.0, unit: s, tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (taua)"}
tau: {value: 2.0, unit: s, tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (tau)"}
b: {value: 0.5, unit: m/s^2, tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (b)"}
tau_i: {value: 720.0, unit: s, tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (tauI = 12*60)"}
p: {value: 85.0, unit: "%", tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular setSVCIN1Param.m (P)"}
gravity: {value: 9.81, unit: m/s^2, tag: verified, source: "wachan459/6DoF-SVC_model-IN1_Vestibular sixdofSVC_IN1_public.m (|g| renormalised to 9.81)"}
