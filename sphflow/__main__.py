from .run.stopping import main

main()
