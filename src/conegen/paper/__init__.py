"""The paper's numerical examples (Greenhill, Bickford & Nelson 1985, section Numerical Examples)."""
