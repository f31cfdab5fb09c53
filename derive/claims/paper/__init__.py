"""Claims of Chidzonga & Eitelberg, "Controlling velocity and steering for bicycle
stabilization", checked against ``derive.models.plant``.

Policy: each printed equation is checked against the model (``derive.models.plant``, derived from the
paper's own assumptions) and, for design steps, against the printed equations it is derived
from; an error carried over from an earlier equation is stated in the note, not counted again,
except where the claim is itself a number about the bicycle. Numerical and simulation claims
use the paper's nominal values and the choices of ``derive.models.plant.CHOICES`` (J = M l^2,
tau1 = tau2 = 0.05 s) and of ``bikegen.rocking`` (loop wiring, reference period); the note
says when a verdict changes with a choice, and how.

Simulations here step the plant with a CasADi function built from ``derive.models.plant`` (the graph
the kernels are printed from), not with generated/, so that the ledger does not depend on a
previous run of the code generator.

One module per part of the paper (printed forms: ``derive.references.chidzonga_eitelberg``),
each with ``claims()``:

  kinematics      Sec. 2.3-2.4: kinematics (1)-(6), the tilt model (7)
  linearization   Sec. 3 and the Appendix: state model (8)-(10), linearization (11)-(15),
                  transfer functions (16)
  rocking_design  Sec. 4: the rocking controller (17)-(24), its numbers, Fig. 8
  tilt_control    Sec. 5 (and 7): the tilt controller (25)-(27), Fig. 10

and the shared ones: common (symbols, exact zero test, operating point and Jacobians),
simulations (the nonlinear runs and closed loops; the only user of ``bikegen.rocking``), ledger
(the rows).
"""

from . import kinematics, linearization, rocking_design, tilt_control
from .ledger import SOURCE

__all__ = ["SOURCE", "PARTS", "claims"]

#: The parts of the paper, in ledger order.
PARTS = (kinematics, linearization, rocking_design, tilt_control)


def claims():
    """All claims of the paper, in ledger order."""
    out = []
    for part in PARTS:
        out.extend(part.claims())
    return out
