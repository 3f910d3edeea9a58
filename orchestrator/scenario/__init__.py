"""What is connected: :mod:`.schema` (the scenario file: its YAML, schema and ``--set``), :mod:`.system` (a
loaded scenario resolved against its FMUs into the System the engine steps), :mod:`.values` (variable names and
values), :mod:`.channels` (what a channel is), :mod:`.events` (the scenario's events and the actions they take),
:mod:`.input_table` (tabulated inputs)."""
