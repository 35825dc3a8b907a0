# An asymptotically optimal profile: BIT* for the whole budget, then the same shortcutting.
description: BIT* for 0.5 s per query (shorter paths, slower); otherwise the default settings.
algorithm: BITstar
time_limit: 0.5
try_direct: true
