"""strip_sim: the plant simulator node of the strip stabilizer (docs/plant.md)."""

import os

# One BLAS thread (set before numpy loads): the plant's small matrix products are
# several times slower with threads fighting for two cores.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')
