"""Hand-written numerical procedures that both the derivations (derive/) and the runtime
(bikegen/) use, importing neither: installed as ``bikegen.numerics``; the C counterparts are
in csrc/."""
