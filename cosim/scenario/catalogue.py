"""The thesis's threat catalogue (Chapter 2.1, after its reference 17)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class ThreatType:
    name: str
    range_m: float
    pok: float
    description: str


THREAT_TYPES: dict[str, ThreatType] = {
    t.name: t
    for t in (
        ThreatType("KS-19", 4000.0, 0.4, "KS-19 100 mm anti-aircraft artillery"),
        ThreatType("SA-7", 5000.0, 0.5, "SA-7 Grail man-portable SAM"),
        ThreatType("Crotale", 10000.0, 0.8, "Crotale SAM"),
        ThreatType("SA-2", 30000.0, 0.8, "SA-2 SAM"),
    )
}
