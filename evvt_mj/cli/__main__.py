# evvt_mj.cli.__main__: `python -m evvt_mj.cli` is the `evvt` command.
import sys

from . import main

sys.exit(main())
