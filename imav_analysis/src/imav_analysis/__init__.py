"""Bag analysis of the IMAV stack: estimates against ground truth, the paper's Table I and figures."""
