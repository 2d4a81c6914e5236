"""What becomes of fuzzylite's own FIS and FCL exports of its examples (made at test time by
Debian's fuzzylite 6 command line from the installed pyfuzzylite's FLL files), file by file.

("refused", text): fuzzynav refuses it, and its reasons contain ``text``; ("mismatch",
text): it converts and its worst row is ``text``. Every other file agrees to 1e-3 of the
range. A FIS file that fuzzylite wrote says so on its first line and is read with
fuzzylite's centroid (1000 midpoints; MATLAB's 101 samples would be ~4e-3 off).
terms/arc and terms/semi_ellipse: fuzzylite 6 has no such terms and writes an empty file;
fuzzylite writes a rule that tests an output (a chained engine) as one testing nothing.
"""

from __future__ import annotations

_CHAINED = "FIS cannot hold chained rules"
_EMPTY = "the file is empty"
FIS: dict[str, tuple[str, str]] = {
    "mamdani/laundry": ("refused", _CHAINED),           # fuzzylite writes 0s for an output
    "mamdani/simple_dimmer_chained": ("refused", _CHAINED),   # tested by a rule
    "mamdani/simple_dimmer_inverse": ("refused", _CHAINED),
    "takagi_sugeno/approximation": ("refused", "unknown variable 'outputFx'"),
    "takagi_sugeno/octave/sugeno_tip_calculator": ("refused", "hedged consequents"),
    "terms/arc": ("refused", _EMPTY),
    "terms/semi_ellipse": ("refused", _EMPTY),
    "tsukamoto/tsukamoto": ("mismatch", "Sigmoids at row 0"),   # fuzzylite: inf
}
FCL: dict[str, tuple[str, str]] = {
    "hybrid/obstacle_avoidance": ("refused", "singleton"),
    "hybrid/tipper": ("refused", "singleton"),
    "mamdani/all_terms": ("refused", "Sigmoid"),
    "mamdani/laundry": ("refused", "METHOD : MM"),
    "mamdani/matlab/mam21": ("refused", "Bell"),
    "mamdani/matlab/mam22": ("refused", "Bell"),
    "mamdani/matlab/tank": ("refused", "AND : PROD"),
    "mamdani/matlab/tank2": ("refused", "AND : PROD"),
    "mamdani/obstacle_avoidance": ("refused", "ACT : PROD"),
    "mamdani/octave/investment_portfolio": ("refused", "ZShape"),
    "mamdani/octave/mamdani_tip_calculator": ("refused", "ACCU : ASUM"),
    "mamdani/simple_dimmer_chained": ("refused", "Cosine"),
    "mamdani/simple_dimmer_inverse": ("refused", "Cosine"),
    "takagi_sugeno/approximation": ("refused", "singleton"),
    "takagi_sugeno/matlab/fpeaks": ("refused", "Bell"),
    "takagi_sugeno/matlab/invkine1": ("refused", "Bell"),
    "takagi_sugeno/matlab/invkine2": ("refused", "Bell"),
    "takagi_sugeno/matlab/juggler": ("refused", "Bell"),
    "takagi_sugeno/matlab/membrn1": ("refused", "Bell"),
    "takagi_sugeno/matlab/membrn2": ("refused", "Bell"),
    "takagi_sugeno/matlab/slbb": ("refused", "Bell"),
    "takagi_sugeno/matlab/slcp": ("refused", "Bell"),
    "takagi_sugeno/matlab/slcp1": ("refused", "expected at least 1 entry"),
    "takagi_sugeno/matlab/slcpp1": ("refused", "expected at least 1 entry"),
    "takagi_sugeno/matlab/sltbu_fl": ("refused", "ZShape"),
    "takagi_sugeno/matlab/sugeno1": ("refused", "Linear"),
    "takagi_sugeno/matlab/tanksg": ("refused", "singleton"),
    "takagi_sugeno/matlab/tippersg": ("refused", "Linear"),
    "takagi_sugeno/obstacle_avoidance": ("refused", "singleton"),
    "takagi_sugeno/octave/cubic_approximator": ("refused", "Linear"),
    "takagi_sugeno/octave/heart_disease_risk": ("refused", "singleton"),
    "takagi_sugeno/octave/linear_tip_calculator": ("refused", "Linear"),
    "takagi_sugeno/octave/sugeno_tip_calculator": ("refused", "singleton"),
    "takagi_sugeno/simple_dimmer": ("refused", "singleton"),
    "terms/arc": ("refused", "FUNCTION_BLOCK"),
    "terms/bell": ("refused", "Bell"),
    "terms/binary": ("refused", "Binary"),
    "terms/concave": ("refused", "Concave"),
    "terms/constant": ("refused", "singleton"),
    "terms/cosine": ("refused", "Cosine"),
    "terms/function": ("refused", "Function"),
    "terms/gaussian_product": ("refused", "GaussianProduct"),
    "terms/linear": ("refused", "Linear"),
    "terms/pi_shape": ("refused", "PiShape"),
    "terms/semi_ellipse": ("refused", "FUNCTION_BLOCK"),
    "terms/sigmoid": ("refused", "Sigmoid"),
    "terms/sigmoid_difference": ("refused", "SigmoidDifference"),
    "terms/sigmoid_product": ("refused", "SigmoidProduct"),
    "terms/spike": ("refused", "Spike"),
    "terms/zs_shape": ("refused", "ZShape"),
    "tsukamoto/tsukamoto": ("refused", "Bell"),
}
