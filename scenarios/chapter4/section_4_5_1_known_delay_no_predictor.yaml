# Section 4.5.1, known delay (Figure 4.4): D = 0.2 s, K = -[2I, 3I], hover at [0, 0, -1] m from [0, 0, -0.8] m,
# yaw 0.2 + 0.2 sin(0.3 t) (|psi_dot| <= 0.06 < epsilon = 0.1 of LMI (4.19)).
#   pred:  predictor (4.14a) with the K_e printed in Section 4.5.1 (LMI (4.19), epsilon = 0.1, D_max = 0.3 s);
#          OFF (DLY_PRED_ON = 0): the controller gets the delayed measurement x_D.
#   plant: ideal-attitude plant: the attitude follows (phi_d, theta_d, psi_d) exactly, the model the
#   analysis of Chapter 4 is proved on.
#   outer: u = K x in N^psi, x = [p^psi; v^psi] (4.43), K = -[2I, 3I], mapped to (T, phi_d, theta_d) by (4.45)
#          with the corrected (4.45c) (docs/explanation/thesis-notes.md).
#   Vicon: position and velocity reach the predictor over a link with delay D = 0.2 s.
base: section_4_5_1_known_delay_predictor.yaml
name: section-4.5.1-known-delay-no-predictor
components:
  pred:
    parameters: {enabled: false}
