de: [[1, 1], [0, 1], [0, 0]]
params: { motor: { inertia: !!binary 0.5 } }
