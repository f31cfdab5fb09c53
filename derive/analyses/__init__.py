"""Analyses of linearized models for any number of degrees of freedom (derive time, SymPy)."""
