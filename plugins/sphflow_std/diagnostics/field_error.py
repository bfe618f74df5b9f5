"""A fluid field against the scene's exact one: the velocity of Poiseuille, Couette and
Taylor-Green (``velocity_error``), the hydrostatic tank's pressure (``pressure_error``).

Each records the relative L2 error sqrt(sum V |f - f_ex|^2 / sum V |f_ex|^2) over the fluid
particles (NaN while the exact field is zero, e.g. a start from rest) and the largest particle
error over max |f_ex|. Next to a free surface the kernel's truncated support makes the SPH field
least accurate; both include those rows.
"""
import numpy as np

from sphflow.plugin import Options, Variable


def relative_errors(vol: np.ndarray, value: np.ndarray, exact: np.ndarray) -> tuple[float, float]:
    """(relative L2 error, largest error over max |f_ex|) of a scalar (N,) or vector (N, dim) field."""
    def squared(a):
        return a * a if a.ndim == 1 else (a * a).sum(axis=1)

    exact2, error2 = squared(exact), squared(value - exact)
    norm2 = float(np.sum(vol * exact2))
    scale = float(np.sqrt(exact2.max())) if len(exact2) else 0.0
    if norm2 == 0.0 or scale == 0.0:
        return float("nan"), float("nan")
    return float(np.sqrt(np.sum(vol * error2) / norm2)), float(np.sqrt(error2.max()) / scale)


class FieldError:
    """The errors ``<quantity>_error_l2`` and ``_max`` of the frame's ``attribute`` against the
    scene field ``exact_<quantity>(opts, ctx, x, t)``."""

    options = Options

    def __init__(self, quantity: str, attribute: str):
        self.quantity, self.attribute = quantity, attribute
        self.name = f"{quantity}_error"
        self.scene_fields = (f"exact_{quantity}",)

    def variables(self, dim, opts):
        exact = f"the scene's exact {self.quantity} field"
        return {
            f"{self.name}_l2": Variable("1", f"relative L2 error of the fluid {self.quantity} against the exact field",
                                        error_of=exact),
            f"{self.name}_max": Variable("1", f"largest |error| of the {self.quantity} over its exact maximum",
                                         error_of=exact),
        }

    def compute(self, frame, opts):
        exact = frame.scene_field(self.scene_fields[0], frame.x, frame.t)
        l2, largest = relative_errors(frame.volume, getattr(frame, self.attribute), exact)
        return {f"{self.name}_l2": l2, f"{self.name}_max": largest}


VELOCITY = FieldError("velocity", "v")
PRESSURE = FieldError("pressure", "p")
