/* Siconos plugin for bench/sim_vs_siconos.py: the Section 4.2 ball on the
 * idealised surface of Fig. 1c, as a LagrangianRheonomousR.
 *
 *   gap        y    = h(q, t) = x          (every impact at height 0)
 *   Jacobian   dh/dq = [1]
 *   hDot       dh/dt = -v_v                (the surface imposes v_v = v_s tan xi),
 * so the relative normal velocity at level 1 is ydot = xdot - v_v and
 * NewtonImpactNSL(e) gives xdot_E = -e xdot_S + v_v (1 + e) (paper Eq. (3)).
 *
 * Signature FPtr4 (siconos/kernel/PluginTypes.hpp):
 *   void f(unsigned int sizeQ, double* q, double time,
 *          unsigned int sizeY, double* out, unsigned int sizeZ, double* z)
 * v_v comes from the compile-time macro BALL_VV (m/s), which the script sets
 * from the scene (v_s tan xi), so this file hard-codes no scene numbers.
 * Built at run time into a temporary directory:
 *   cc -O2 -shared -fPIC -DBALL_VV=0.699268... -o /tmp/.../siconos_ball_plugin.so this.c
 */
#ifndef BALL_VV
#error "compile with -DBALL_VV=<imposed vertical velocity v_v in m/s>"
#endif

void ball_h(unsigned int sizeQ, double* q, double time, unsigned int sizeY, double* y,
            unsigned int sizeZ, double* z) {
  (void)sizeQ;
  (void)time;
  (void)sizeY;
  (void)sizeZ;
  (void)z;
  y[0] = q[0];
}

void ball_jachq(unsigned int sizeQ, double* q, double time, unsigned int sizeY, double* jac,
                unsigned int sizeZ, double* z) {
  (void)sizeQ;
  (void)q;
  (void)time;
  (void)sizeY;
  (void)sizeZ;
  (void)z;
  jac[0] = 1.0;
}

void ball_hdot(unsigned int sizeQ, double* q, double time, unsigned int sizeY, double* hdot,
               unsigned int sizeZ, double* z) {
  (void)sizeQ;
  (void)q;
  (void)time;
  (void)sizeY;
  (void)sizeZ;
  (void)z;
  hdot[0] = -(BALL_VV);
}
