"""python3 -m kestrel.plot INPUT --out DIR (what scripts/plot runs)."""
import sys

from .command import main

sys.exit(main())
