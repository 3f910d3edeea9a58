# Section 4.6 (Figures 4.11-4.13, experiment, here simulated): total delay D = 0.125 s
# (0.025 s Vicon + 0.1 s added), controller (4.48) u = -4 v^psi - 2 p^psi, predictor (4.30)-(4.31) with
# D0 = 0.12 s, Delta D = 0.05 s and the K~_e printed in Section 4.6; circle of radius 0.3 m at 0.04 pi m/s, height -1 m.
#   (--set pred.enabled=false gives the run without the predictor, Figure 4.11.)
#   plant: ideal-attitude plant: the attitude follows (phi_d, theta_d, psi_d) exactly, the model the
#   analysis of Chapter 4 is proved on.
#   outer: u = K x in N^psi, x = [p^psi; v^psi] (4.43), K = -[2I, 4I], mapped to (T, phi_d, theta_d) by (4.45)
#          with the corrected (4.45c) (docs/explanation/thesis-notes.md).
#   Vicon: position and velocity reach the predictor over a link with delay D = 0.125 s.
base: section_4_6_hover.yaml
name: section-4.6-circle
components:
  ref:
    parameters:
      trajectory: circle
      radius: 0.3
      speed: 0.12566370614359174
      center: [0.0, 0.0, -1.0]
      point: [0.0, 0.0, -1.2]   # the FMU's default (the hover's point is not used on a circle)
