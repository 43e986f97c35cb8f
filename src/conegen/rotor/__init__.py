"""The rotor layer: models (``model``), model files (``model_file``: TOML keys, types and units),
the assembled system and its DOF table (``system``), node elements in global matrices
(``stamp``), the per-speed pencil (``pencil``) and export of the matrices (``export``)."""
