# render/: off-screen OpenGL (OSMesa) context, scene drawing, compositing.
