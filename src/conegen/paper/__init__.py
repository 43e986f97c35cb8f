"""The paper's numerical examples (Greenhill, Bickford & Nelson 1985, section Numerical Examples)
and the report: ``chimney`` and ``spectral`` (Example 1), ``stepped`` (Example 2), ``elasticity``
(Example 3), ``report`` (the folder ``conegen report`` writes); ``requirements`` names what the
``paper`` extra must install before any of them is imported."""
