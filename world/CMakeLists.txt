# world/: the simulated NEXTAGE tool-use world.
