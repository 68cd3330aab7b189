from ressort.cli.main import main

raise SystemExit(main())
