"""What moves: fibers, free spheres and the :class:`System` that holds them, the rigid-body
constraint (sphere kinematics from body motion), body stresslets and random suspensions."""
