# seeds are integers
seed: seven
