"""Past the threshold: the nonlinear 2-D lifted sheet (stage 1)."""
