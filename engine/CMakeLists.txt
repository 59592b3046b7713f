# engine: generic batch machinery (config, grid, task graph, artefact cache, results, CLI). No geometry.
