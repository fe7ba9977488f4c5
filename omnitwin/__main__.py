import sys

from omnitwin.cli import main

sys.exit(main())
