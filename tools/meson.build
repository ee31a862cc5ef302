# Programs for people (demo, simulator, benchmark, evaluation) live here.
