"""The laws of the links of a modal transient beyond CHOC's contact and fluid film
(longtail_nonlinear.md §2–§7): one module per law, each a kernel of scalars and arrays
shared by every scheme that evaluates it (compiled like the rest of ``numerics``).

The link machinery (§2) is the choc arrays of ``problem.py``: CHOC, ANTI_SISM and
FLAMBAGE links are numbered in that order and share one table each for flags, parameters,
modal shapes, geometry, state and archive columns; ``layout.F_LAW`` says which law a
link follows, and ``forces.choc_contribution`` dispatches on it. Per link, the state the
reference keeps in its 14-value save array maps onto the archive columns (``layout.O_*``,
``SAVE_SLOTS`` below) and the crush of FLAMBAGE onto ``layout.S_CRUSH``.

How each scheme passes and updates that state (§2.4), as the reference does:

- every evaluation mutates the link state; nothing is rolled back (DEVOGE half steps,
  RUNGE_KUTTA stages, rejected ADAPT attempts);
- a run starts with the crush of ETAT_INIT / RESULTAT (``layout.P_CRUSH_INIT``) and
  every other piece of link state at zero;
- ADAPT keeps two save arrays: the accepted one (archived for the old end of a step) and
  the trial one, which restarts at zero in every run (a restarted buckled FLAMBAGE loses
  its crush for one evaluation) and of which only the first 14 reals, stored slot by
  slot over the links, are copied into the accepted one (``copy_saved_slots``).

The nodal relations RELA_EFFO_DEPL / RELA_EFFO_VITE are not links: ``relations.py``.
"""
