"""Memory the bake's numpy temporaries come from.

glibc's malloc serves a block above its mmap threshold (128 KiB at first) from fresh pages of its
own, and gives them back to the system when it is freed; freeing one raises the threshold to that
block's size (up to 32 MiB) and the trim threshold to twice it, after which blocks that size stay
in the heap and are reused. So a process's first bake made its chunk temporaries (a few MiB
each) from fresh pages again and again, each page a fault: Kummer at N = 256 had 120 thousand
faults in its first bake and 8 thousand in its second, and took a fifth longer (bench/bake.md
measures each bake in a fresh process). ``raise_mmap_threshold`` allocates one block just under
the threshold's cap, untouched, and frees it, so the first bake starts where a second would.
Other allocators (macOS, Windows, musl) take it as one big allocation and free, nothing more.
"""

import numpy as np

_MMAP_THRESHOLD_MAX = 32 << 20  # glibc's DEFAULT_MMAP_THRESHOLD_MAX on 64-bit systems
_done = []


def raise_mmap_threshold():
    """Once a process: malloc and free one block of 31 MiB (numpy's empty: no page is touched)."""
    if not _done:
        np.empty((_MMAP_THRESHOLD_MAX - (1 << 20)) // 8)
        _done.append(True)
