"""Build-time derivation of the conical Timoshenko rotor element.

Greenhill, Bickford & Nelson, "A Conical Beam Finite Element for Rotor Dynamics
Analysis", ASME J. Vib. Acoust. Stress Reliab. Des. 107 (1985) 421-430.

The derivation is a compiler in stages, one module per stage:

``section``        analysis: the tapered hollow section, eqs (1)-(4).
``kinematics``     analysis: the 12 degrees of freedom and the shape functions
                   psi, phi, chi, eqs (6)-(8) and the appendix.
``energy``         analysis: the kinetic and potential energies, the dissipation
                   function and the unbalance work (rebuilt from Nelson 1980,
                   Zorzi & Nelson 1977); each term names the matrix it yields
                   and carries its kernel's metadata (function, inputs, shape,
                   constant, magnitude factors).
``moments``        representation: exact integration over xi in [0, 1] of
                   polynomial products by moment tables (Fractions, no
                   ``integrate``).
``representation`` representation: every matrix as prefactor times
                   integer-coefficient polynomials, and the paper's array format
                   (equal entries grouped).
``codegen``        code generation: the NumPy and C99 kernel expressions.
``emit``           formatting: Jinja2 templates (prose in ``templates/partials/``)
                   render the representation, built once, into the files of
                   ``generated/``.
``write``          the atomic swap of the whole folder.

``python -m derive generate`` regenerates ``generated/``; ``python -m derive
check`` regenerates into a temporary folder and fails on any byte of difference
(``--update`` rewrites ``generated/``).

SymPy and Jinja2 are needed here only; the runtime package ``conegen`` never
imports them.
"""
