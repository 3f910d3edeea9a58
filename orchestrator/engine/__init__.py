"""How a system is stepped and who watches or changes it: :mod:`.master` (the co-simulation master),
:mod:`.signal_history` and :mod:`.channel_models` (plain delay lines and channel links), :mod:`.manipulators`
(events' override and bias of outputs), :mod:`.events` (the runner that fires a scenario's events),
:mod:`.observers` and :mod:`.stability` (they watch a run and may stop it), :mod:`.simulation` (one run, in a
process of its own) and :mod:`.results` (its results folder)."""
