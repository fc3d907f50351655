"""Closed-form models: the seed's two-link arm (eq. 2.69–2.71,
:mod:`~robustarm.models.closed_form.two_link`) and the SCARA of §4.1
(:mod:`~robustarm.models.closed_form.scara`). Their kernels take a packed parameter array and
broadcast over leading batch axes; the compiled engine compiles the same kernels."""
