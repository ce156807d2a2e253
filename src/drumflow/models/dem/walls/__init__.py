"""The drum as bodies with prescribed motion: the cylinder wall (:mod:`.cylinder`), the flat end walls
(:mod:`.end_walls`), the lifters (:mod:`.lifters`), their motion and the rocking gravity
(:mod:`.motion`)."""

END_WALL_MODES = {"rotating": 0, "static": 1, "periodic": 2}
