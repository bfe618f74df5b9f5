"""Linear and angular momentum: what MG conserves exactly and Morris only in part."""
import numpy as np

from sphflow.plugin import Options, Variable


def _units(dim, extra):
    depth = "" if dim == 3 else f" m-{3 - dim}"
    return f"kg m{extra} s-1{depth}"


class Momentum:
    name = "momentum"
    options = Options

    def variables(self, dim, opts):
        out = {f"momentum_{'xyz'[k]}": Variable(_units(dim, ""), f"linear momentum, {'xyz'[k]}") for k in range(dim)}
        if dim == 2:
            out["angular_momentum"] = Variable(_units(dim, "2"), "angular momentum about the origin")
        elif dim == 3:
            out.update({f"angular_momentum_{'xyz'[k]}": Variable(_units(dim, "2"), f"angular momentum about the origin, {'xyz'[k]}") for k in range(3)})
        return out

    def compute(self, frame, opts):
        mv = frame.m[:, None] * frame.v
        out = {f"momentum_{'xyz'[k]}": float(mv[:, k].sum()) for k in range(frame.dim)}
        if frame.dim == 2:
            out["angular_momentum"] = float(np.sum(frame.x[:, 0] * mv[:, 1] - frame.x[:, 1] * mv[:, 0]))
        elif frame.dim == 3:
            L = np.cross(frame.x, mv).sum(axis=0)
            out.update({f"angular_momentum_{'xyz'[k]}": float(L[k]) for k in range(3)})
        return out


DIAGNOSTIC = Momentum()
