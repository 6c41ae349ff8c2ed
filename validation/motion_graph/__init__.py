"""Chapter ``motion_graph``: an independent numpy computation of Kovar et al.'s aligned frame
distance (:mod:`.distance`: the FK of validation/mocap/bvh_fk.py, Gram matrices of the joint
coordinates summed over shifted windows, and a weighted 2D Kabsch alignment by SVD for spot
checks), compared with the matrix the core writes (`pantin motion_graph matrix`)."""
