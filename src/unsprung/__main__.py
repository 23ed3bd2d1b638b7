from unsprung.cli import main

raise SystemExit(main())
