name: sample
description: open loop, PPF at 600 kgf, tension step to 800 kgf
phases:
  - {name: open loop 600 kgf, duration_s: 4.0, k_ppf: 0.0, k_int: 0.0}
  - {name: PPF 600 kgf, duration_s: 4.0, k_ppf: 2000.0, k_int: 10.0}
  - {name: PPF 800 kgf, duration_s: 4.0, k_ppf: 2600.0, tension_kgf: 800.0}
