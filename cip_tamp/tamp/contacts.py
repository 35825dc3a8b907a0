"""Which arm contacts a run reports as unexpected: every one outside an approach or a skill's own contact.

Why a rule of its own: a report's ``unexpected_contacts`` -- and so ``evaluate``'s and ``bench
composition``'s ``runs_with_unexpected_contacts`` -- must count exactly the contacts issue #28 forbids:
an arm contact outside an approach or a policy phase. Γ closing, π and Γ opening ("open") are the skill's
contact with its part (the grasp and policy phases); an approach may touch the handle it goes for. After
the release the hand leaves the part it held (the retreat, or a recovery where no retreat was planned):
touching *that* part then is the skill letting go; touching anything else is not -- except, in a recovery,
what the arm already touched when it began (left there by π, e.g. a wrist on a door pushed to its stop:
:func:`~cip_tamp.tamp.leaving.touching`). A transit touches nothing. Before this rule only transits
counted, so a wrist that stayed on an opened door while the hand retreated from the drawer behind it went
unreported (kitchen scene 0).
"""

from __future__ import annotations

from collections.abc import Iterable

from cip_tamp.control import ExecutionReport

SKILL_PHASES = ("approach", "open")  # touching anything here is the skill's own contact
LEAVING_PHASES = ("retreat", "recover")  # the hand leaving the part it released: touching that part is fine


def unexpected_touches(reports: Iterable[ExecutionReport], released: frozenset[str]) -> list[str]:
    """The touches of ``reports`` a run reports (``"retreat: panda_link7 touched cabinet1/door1"``);
    ``released`` holds the ``object/link`` names of the part the hand last let go of."""
    out = []
    for r in reports:
        if r.phase in SKILL_PHASES:
            continue
        for link, obj, olink in sorted(r.touches):
            if r.phase in LEAVING_PHASES and f"{obj}/{olink}" in released:
                continue
            out.append(f"{r.phase}: {link} touched {obj}/{olink}")
    return out
