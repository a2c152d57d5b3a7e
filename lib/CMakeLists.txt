# lib/: the bottom layer. Each sub-folder is one library target:
#   core/  file formats (HDF5 helpers, .npy, dataset), gradient checker, optimisers, progress,
#          the MPI ranks of a run (ranks.hpp; MPI optional)
#   nn/    CAE layers, loss and the CAE model with its checkpoint
#   mtrnn/ the multiple-timescale RNN, BPTT, recognition and its checkpoint
add_subdirectory(core)
add_subdirectory(nn)
add_subdirectory(mtrnn)
