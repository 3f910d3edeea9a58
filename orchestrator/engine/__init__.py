"""How a system is stepped and who watches it: :mod:`.master` (the co-simulation master), :mod:`.signal_history`
and :mod:`.channel_models` (plain delay lines and channel links), :mod:`.observers` and :mod:`.stability` (they
watch a run and may stop it), :mod:`.simulation` (one run, in a process of its own) and :mod:`.results` (its
results folder)."""
