(* nbm symbolic model: n = 2 branches, N = 8 degrees of freedom *)
(* q = [phi0, phi1, phi2, y1.1, y1.2, y2, z2, w1] *)
(* cam of branch 1 on phi1: cam[1][phi[1][t]] is the position function of branch 1 at phi1 - phase1 *)
(* cam of branch 2 on phi2: cam[2][phi[2][t]] is the position function of branch 2 at phi2 - phase2 *)
q = {phi[0][t], phi[1][t], phi[2][t], y[1, 1][t], y[1, 2][t], y[2][t], z[2][t], w[1][t]};

(* element forces, positive in compression *)
T[1] = k[1]*phi[0][t] - k[1]*phi[1][t] + bk[1]*phi[0]'[t] - bk[1]*phi[1]'[t];
T[2] = k[2]*phi[1][t] - k[2]*phi[2][t] + bk[2]*phi[1]'[t] - bk[2]*phi[2]'[t];
F[1, 1] = c[1, 1]*w[1][t] - c[1, 1]*y[1, 1][t] + b[1, 1]*w[1]'[t] - b[1, 1]*y[1, 1]'[t];
F[2] = -c[2]*y[2][t] - b[2]*y[2]'[t];
H[1, 1] = cp[1, 1]*cam[1][phi[1][t]] + cp[1, 1]*y[1, 1][t] + bp[1, 1]*cam[1]'[phi[1][t]]*phi[1]'[t] + bp[1, 1]*y[1, 1]'[t] + g[1, 1];
F[1, 2] = c[1, 2]*y[1, 1][t] - c[1, 2]*y[1, 2][t] + b[1, 2]*y[1, 1]'[t] - b[1, 2]*y[1, 2]'[t];
H[1, 2] = cp[1, 2]*cam[1][phi[1][t]] + cp[1, 2]*y[1, 2][t] + bp[1, 2]*cam[1]'[phi[1][t]]*phi[1]'[t] + bp[1, 2]*y[1, 2]'[t] + g[1, 2];
H[2] = cp[2]*cam[2][phi[2][t]] + cp[2]*y[2][t] + bp[2]*cam[2]'[phi[2][t]]*phi[2]'[t] + bp[2]*y[2]'[t] + g[2];
G[2] = ca[2]*y[2][t] - ca[2]*z[2][t] + ba[2]*y[2]'[t] - ba[2]*z[2]'[t];
S[1] = K[1, 1]*w[1][t] + B[1, 1]*w[1]'[t];

(* residual (Newton-Euler, left side minus right side) *)
r = ConstantArray[0, 8];
r[[1]] = J[0]*phi[0]''[t] - M0[t, phi[0][t], phi[0]'[t]] + T[1];
r[[2]] = J[1]*phi[1]''[t] - T[1] + T[2] + F[1, 1]*cam[1]'[phi[1][t]];
r[[3]] = J[2]*phi[2]''[t] - T[2] + F[2]*cam[2]'[phi[2][t]];
r[[4]] = m[1, 1]*(cam[1]'[phi[1][t]]*phi[1]''[t] + cam[1]''[phi[1][t]]*phi[1]'[t]^2 + y[1, 1]''[t]) - F[1, 1] + H[1, 1] + F[1, 2];
r[[5]] = m[1, 2]*(cam[1]'[phi[1][t]]*phi[1]''[t] + cam[1]''[phi[1][t]]*phi[1]'[t]^2 + y[1, 2]''[t]) - F[1, 2] + H[1, 2];
r[[6]] = m[2]*(cam[2]'[phi[2][t]]*phi[2]''[t] + cam[2]''[phi[2][t]]*phi[2]'[t]^2 + y[2]''[t]) - F[2] + H[2] + G[2];
r[[7]] = ma[2]*(cam[2]'[phi[2][t]]*phi[2]''[t] + cam[2]''[phi[2][t]]*phi[2]'[t]^2 + z[2]''[t]) - G[2];
r[[8]] = mb[1]*w[1]''[t] + F[1, 1] + S[1];

(* Mj = dr/dq'' *)
Mj = ConstantArray[0, {8, 8}];
Mj[[1, 1]] = J[0];
Mj[[2, 2]] = J[1];
Mj[[3, 3]] = J[2];
Mj[[4, 2]] = m[1, 1]*cam[1]'[phi[1][t]];
Mj[[4, 4]] = m[1, 1];
Mj[[5, 2]] = m[1, 2]*cam[1]'[phi[1][t]];
Mj[[5, 5]] = m[1, 2];
Mj[[6, 3]] = m[2]*cam[2]'[phi[2][t]];
Mj[[6, 6]] = m[2];
Mj[[7, 3]] = ma[2]*cam[2]'[phi[2][t]];
Mj[[7, 7]] = ma[2];
Mj[[8, 8]] = mb[1];

(* Mb (terms that vanish with q') *)
Mb = ConstantArray[0, {8, 8}];
Mb[[1, 1]] = bk[1];
Mb[[1, 2]] = -bk[1];
Mb[[2, 1]] = -bk[1];
Mb[[2, 2]] = bk[1] + bk[2];
Mb[[2, 3]] = -bk[2];
Mb[[2, 4]] = -b[1, 1]*cam[1]'[phi[1][t]];
Mb[[2, 8]] = b[1, 1]*cam[1]'[phi[1][t]];
Mb[[3, 2]] = -bk[2];
Mb[[3, 3]] = bk[2];
Mb[[3, 6]] = -b[2]*cam[2]'[phi[2][t]];
Mb[[4, 2]] = m[1, 1]*cam[1]''[phi[1][t]]*phi[1]'[t] + bp[1, 1]*cam[1]'[phi[1][t]];
Mb[[4, 4]] = b[1, 1] + bp[1, 1] + b[1, 2];
Mb[[4, 5]] = -b[1, 2];
Mb[[4, 8]] = -b[1, 1];
Mb[[5, 2]] = m[1, 2]*cam[1]''[phi[1][t]]*phi[1]'[t] + bp[1, 2]*cam[1]'[phi[1][t]];
Mb[[5, 4]] = -b[1, 2];
Mb[[5, 5]] = b[1, 2] + bp[1, 2];
Mb[[6, 3]] = m[2]*cam[2]''[phi[2][t]]*phi[2]'[t] + bp[2]*cam[2]'[phi[2][t]];
Mb[[6, 6]] = b[2] + bp[2] + ba[2];
Mb[[6, 7]] = -ba[2];
Mb[[7, 3]] = ma[2]*cam[2]''[phi[2][t]]*phi[2]'[t];
Mb[[7, 6]] = -ba[2];
Mb[[7, 7]] = ba[2];
Mb[[8, 4]] = -b[1, 1];
Mb[[8, 8]] = b[1, 1] + B[1, 1];

(* Mc (terms linear in q) *)
Mc = ConstantArray[0, {8, 8}];
Mc[[1, 1]] = k[1];
Mc[[1, 2]] = -k[1];
Mc[[2, 1]] = -k[1];
Mc[[2, 2]] = k[1] + k[2];
Mc[[2, 3]] = -k[2];
Mc[[2, 4]] = -c[1, 1]*cam[1]'[phi[1][t]];
Mc[[2, 8]] = c[1, 1]*cam[1]'[phi[1][t]];
Mc[[3, 2]] = -k[2];
Mc[[3, 3]] = k[2];
Mc[[3, 6]] = -c[2]*cam[2]'[phi[2][t]];
Mc[[4, 4]] = c[1, 1] + cp[1, 1] + c[1, 2];
Mc[[4, 5]] = -c[1, 2];
Mc[[4, 8]] = -c[1, 1];
Mc[[5, 4]] = -c[1, 2];
Mc[[5, 5]] = c[1, 2] + cp[1, 2];
Mc[[6, 6]] = c[2] + cp[2] + ca[2];
Mc[[6, 7]] = -ca[2];
Mc[[7, 6]] = -ca[2];
Mc[[7, 7]] = ca[2];
Mc[[8, 4]] = -c[1, 1];
Mc[[8, 8]] = c[1, 1] + K[1, 1];

(* Feq *)
Feq = ConstantArray[0, 8];
Feq[[1]] = M0[t, phi[0][t], phi[0]'[t]];
Feq[[4]] = -cp[1, 1]*cam[1][phi[1][t]] - g[1, 1];
Feq[[5]] = -cp[1, 2]*cam[1][phi[1][t]] - g[1, 2];
Feq[[6]] = -cp[2]*cam[2][phi[2][t]] - g[2];
