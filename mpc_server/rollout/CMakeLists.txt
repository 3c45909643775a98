# mpc_server/rollout
