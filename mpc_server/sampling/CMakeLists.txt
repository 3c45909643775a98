# mpc_server/sampling
