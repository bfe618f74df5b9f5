"""The cavity's centreline velocities against Ghia, Ghia & Shin (1982), tables I and II, per frame.

At each output time the fluid velocity is sampled at the tables' interior points by the linear
moving-least-squares fit of ``centrelines`` and compared per lid speed: the RMS and largest
deviation per table. A run's value at its last (steady) frame is what ``sphflow report``
tabulates; ``centrelines.ghia_deviation`` averages snapshots instead, which removes most of the
weakly compressible noise of a single frame.
"""
from sphflow.plugin import Options, Variable

from sphflow_std.scenes import centrelines

SOURCE = "Ghia, Ghia & Shin, J. Comput. Phys. 48 (1982), tables I (u on x = L/2) and II (v on y = L/2)"
TABLES = {"I": "u on the vertical centreline", "II": "v on the horizontal centreline"}


class GhiaDeviation:
    name = "ghia_deviation"
    options = Options
    scene_data = ("ghia_tables",)

    def variables(self, dim, opts):
        out = {}
        for table, what in TABLES.items():
            out[f"ghia_table_{table}_rms"] = Variable("1", f"RMS deviation of {what} from Ghia's table {table}, per lid speed",
                                                       error_of=SOURCE)
            out[f"ghia_table_{table}_max"] = Variable("1", f"largest deviation of {what} from Ghia's table {table}, per lid speed",
                                                       error_of=SOURCE)
        return out

    def compute(self, frame, opts):
        tables = frame.scene_data["ghia_tables"]
        L, U = frame.reference["L"], frame.reference["U"]
        sampled = centrelines.centreline_velocities(frame.x, frame.v, frame.volume, frame.h, L, U, tables)
        return {f"ghia_{key}": value for key, value in centrelines.deviation(tables, sampled).items()}


DIAGNOSTIC = GhiaDeviation()
