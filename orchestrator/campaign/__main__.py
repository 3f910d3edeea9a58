"""``python -m orchestrator.campaign run CAMPAIGN.yaml`` == ``orchestrator campaign run CAMPAIGN.yaml``."""
import sys

from orchestrator.cli.campaign import main

if __name__ == "__main__":
    argv = sys.argv[1:]
    sys.exit(main(argv if argv[:1] in (["campaign"], ["report"]) else ["campaign"] + argv))
