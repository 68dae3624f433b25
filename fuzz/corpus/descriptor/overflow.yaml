de: [[1, 1], [0, 1e9], [0, 0]]
params: { motor: { inertia: 1e309 } }
