"""The tricopter of Hao et al.: two front rotors and a tail rotor on a servo.

- ``tables``: the layouts of tri_params, tri_gains, tri_reference, tri_command and tri_update, the gains'
  defaults, the status, saturation and law codes, the limits, and the ranges and relations
  tri_controller_init checks;
- ``geometry``: the rotors' positions, spins and the servo's axis (Eq. 3);
- ``allocation_entries``: the entries of the allocation matrix the saturating allocation reads, by name;
- ``vehicle``: the vehicle parameter model and its file loader; ``paper.toml``, the paper's vehicle;
- ``templates/``: the hand-written C that codegen/templates/tricopter.in.c includes.
"""
