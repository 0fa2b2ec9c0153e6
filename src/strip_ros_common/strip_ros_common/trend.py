"""The /strip/gap_trend block layout (std_msgs/Float64MultiArray), both ways (no rclpy).

``layout.data_offset`` header values: [start_time_s, sample_period_s, channel numbers...];
then, per channel (dim 0, size n_channels), the gaps [m] and the forces sent [N] (dim 1,
size 2) of each sample (dim 2, size n).  A missing or rejected gap is NaN.
"""

from __future__ import annotations

import numpy as np


def decode_trend(msg) -> list:
    """[(channel, start_s, gaps, forces)] of one /strip/gap_trend block (see topics.py);
    raises ValueError naming what does not fit."""
    dims = msg.layout.dim
    if len(dims) != 3:
        raise ValueError(f'expected 3 dimensions (channel, quantity, sample), got {len(dims)}')
    n_ch, n_q, n = dims[0].size, dims[1].size, dims[2].size
    off = msg.layout.data_offset
    data = np.asarray(msg.data, dtype=float)
    if n_q != 2 or off != 2 + n_ch or data.size != off + n_ch * n_q * n:
        raise ValueError(f'layout {n_ch}x{n_q}x{n} with offset {off} does not fit '
                         f'{data.size} values')
    start_s = float(data[0])
    channels = [int(c) for c in data[2:off]]
    body = data[off:].reshape(n_ch, n_q, n)
    return [(c, start_s, body[i, 0], body[i, 1]) for i, c in enumerate(channels)]
