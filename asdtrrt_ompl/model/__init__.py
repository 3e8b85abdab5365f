"""The physical model: the arm (Pinocchio/coal) and the roadway collision world.

Modules:

* ``kinematics`` — rotations, the modified-DH transform, poses, SE(3) helpers, batched FK;
* ``ik`` — the closed-form inverse kinematics of eqs (1)-(6) and its numerical fallback;
* ``robot`` — the ``Robot``: Pinocchio model, collision bodies, FK, limits (eq (22)), Jacobians;
* ``urdf`` — URDF export of the arm;
* ``workspace`` — Monte Carlo sampling of the TCP workspace (Fig 5);
* ``scene`` — ``SceneObject`` and ``Scene``: the primitives and the coal world;
* ``pointcloud`` — the LiDAR-like cloud and reading .npy/.csv/.ply point files;
* ``scene_io`` — export of the scene to files and its reconstruction from them.
"""
