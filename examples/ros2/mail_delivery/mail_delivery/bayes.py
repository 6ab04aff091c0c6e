"""The discrete Bayes filter over the offices of the loop, as the final project's report has it."""

import math

P_NEXT, P_SAME = 0.95, 0.05
"""motion model: moving on to the next office, or still at the same one"""


def nearest_colour(rgb, codes):
    """The index of the colour code nearest ``rgb`` (Euclidean)."""
    return min(range(len(codes)), key=lambda c: math.dist(codes[c], rgb))


def predict(belief):
    """The belief after driving on to the next office."""
    n = len(belief)
    return [P_NEXT * belief[(i - 1) % n] + P_SAME * belief[i] for i in range(n)]


def update(belief, colour, office_colours, p_correct):
    """The belief after measuring ``colour`` (each wrong colour shares what ``p_correct`` leaves)."""
    p_wrong = (1.0 - p_correct) / (len(set(office_colours)) - 1)
    posterior = [p * (p_correct if office_colours[i] == colour else p_wrong) for i, p in enumerate(belief)]
    total = math.fsum(posterior)
    return [p / total for p in posterior]


def most_likely(belief):
    """The office the belief favours (the last of equals, as the report's loop picks it) and its probability."""
    office = max(range(len(belief)), key=lambda i: (belief[i], i))
    return office, belief[office]
