"""Closed loops from a successor map: the cycles a set of directed edges chains into."""


def closed_loops(successor):
    """The cycles of successor (dict: each vertex to the next, each vertex a tail once), each in
    order from its first vertex met; None where a chain does not close (a vertex with no
    successor, or a path running into a cycle that it is not part of)."""
    loops, seen = [], set()
    for start in successor:
        if start in seen:
            continue
        loop, v = [], start
        while v not in seen:
            seen.add(v)
            loop.append(v)
            v = successor.get(v)
            if v is None:
                return None
        if v != start:
            return None
        loops.append(loop)
    return loops
