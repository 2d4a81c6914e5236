"""The fuzzy inference engine (layer L1, numpy only).

``model`` and ``membership`` describe a rule base; ``engine.Engine`` compiles one for an
arithmetic (``arithmetic.FloatArithmetic`` or ``board.BoardArithmetic``) and runs it.
"""
