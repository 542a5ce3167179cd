"""flexarm: modal and nonlinear analysis of the paper's two-link flexible manipulator."""

__version__ = "0.1.0"
