# Road surfaces: ISO 8608 roughness classes and named rough sections.
# Displacement PSD G_d(n) = G_d(n0) (n / n0)^-w over band_low..band_high (ISO 8608:2016, recalled via
# shared/research/vehicle_bridge_params.md §4.1). Class values are the GEOMETRIC MEANS of each class
# (16 * 4^k * 1e-6 m^3, k = 0 for A); class limits are x/÷ 2 around them.
source: "ISO 8608:2016 Table 1 [R], doubling pattern and rms checked [C] in shared/research/vehicle_bridge_params.md §4.1"
reference_spatial_frequency: {value: 0.1, unit: cycles/m, tag: recalled, source: "ISO 8608:2016, n0"}
waviness: {value: 2.0, unit: "-", tag: recalled, source: "ISO 8608:2016, w"}
band_low: {value: 0.011, unit: cycles/m, tag: recalled, source: "ISO 8608:2016 class band"}
band_high: {value: 2.83, unit: cycles/m, tag: recalled, source: "ISO 8608:2016 class band"}
classes:
  A: {value: 16.0e-6, unit: m^3, tag: recalled, source: "ISO 8608:2016 Table 1, geometric mean"}
  B: {value: 64.0e-6, unit: m^3, tag: recalled, source: "ISO 8608:2016 Table 1, geometric mean"}
  C: {value: 256.0e-6, unit: m^3, tag: recalled, source: "ISO 8608:2016 Table 1, geometric mean"}
  D: {value: 1024.0e-6, unit: m^3, tag: recalled, source: "ISO 8608:2016 Table 1, geometric mean"}
  E: {value: 4096.0e-6, unit: m^3, tag: recalled, source: "ISO 8608:2016 Table 1, geometric mean"}
  F: {value: 16384.0e-6, unit: m^3, tag: recalled, source: "ISO 8608:2016 Table 1, geometric mean"}
  G: {value: 65536.0e-6, unit: m^3, tag: recalled, source: "ISO 8608:2016 Table 1, geometric mean"}
  H: {value: 262144.0e-6, unit: m^3, tag: recalled, source: "ISO 8608:2016 Table 1, geometric mean"}
# A named rough section is a Gaussian profile whose standard deviation, measured within
# [band_low, band_high], is `sd`; it is generated with the ISO 8608 shape (w above) over the full class
# band at the level G_d(n0) = sd^2 / (n0^w ∫ n^-w dn over its band), so it behaves as an equivalent class.
rough_sections:
  salter_unpaved:
    description: "Unpaved section of Salter et al.'s provocative test route (profile range ≈ 87 mm, SD ≈ 7.5 mm)"
    sd: {value: 7.5e-3, unit: m, tag: recalled, source: "Salter et al. 2019, test-route description (spec/excitation.md, Routes)"}
    range: {value: 0.087, unit: m, tag: recalled, source: "Salter et al. 2019 (reported; informational, not enforced)"}
    band_low: {value: 0.1, unit: cycles/m, tag: estimate, source: "assumed measuring band: wavelengths under 10 m"}
    band_high: {value: 2.83, unit: cycles/m, tag: estimate, source: "ISO 8608 class band upper edge"}
