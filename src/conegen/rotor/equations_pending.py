"""TEMPORARY until the element layer's equations module lands (same signatures)."""


def fixed_frame(mass, stiffness, gyroscopic, damping, circulation, spin):
    return mass, damping - spin * gyroscopic, stiffness - spin * circulation


def rotating_frame(mass, stiffness, gyroscopic, damping, spin, quarter_turn):
    return (mass, 2 * spin * mass @ quarter_turn + damping - spin * gyroscopic,
            stiffness - spin**2 * (mass + gyroscopic @ quarter_turn))
