"""Benchmark the WCM against the LP baseline and double description (cdd).

Usage: python benchmarks/wcm.py [--json PATH] [--plot PNG] [--quick]   (same as `mcwcm bench`)
"""

import sys

from mcwcm.cli import main

if __name__ == "__main__":
    sys.exit(main(["bench", *sys.argv[1:]]))
