import sys

from omnitwin.cli.main import main

sys.exit(main())
