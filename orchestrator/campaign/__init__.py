"""Delay-margin campaigns: a base scenario run many times to find, for each variation of its parameters, the
largest communication delay for which the closed loop stays stable.

campaign file -> :mod:`.spec` (schema, variations, per-variation checks) -> :mod:`.search` (bisection or
multisection, replayed from the stored verdicts) -> :mod:`.executor` (local processes or Dask) running
:func:`.worker.execute` (one simulation, classified by orchestrator/engine/stability.py) -> :mod:`.store`
(SQLite, one commit per finished run, resume) -> :mod:`.report` (CSV, Markdown, PNG). :mod:`.engine` drives the loop; the command line
(``orchestrator campaign run``, ``orchestrator report``) is orchestrator/cli/campaign.py.
"""
