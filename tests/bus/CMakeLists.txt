# Tests for bus/.
