"""Strip stabilizer core: FE model, Krylov reduction, PPF stability (ROS-free)."""
