"""SIMBICON's control law (Yin, Loken & van de Panne 2007, §3–§4) for the planar biped of
:mod:`.biped`, written from the paper, plus the chapter's documented ablations.

An FSM of 2N states; state k < N has leg A in stance and row k of the gait's Table 1 row set,
state k + N the same row with the legs swapped. In each state, every joint is driven by PD,
τ = kp (θd − θ) − kd θ̇, with:

- the torso and the swing hip in the world frame (θ, θ̇: the trunk's and the swing thigh's world
  angle and rate), the swing hip's target with the balance feedback θd = θd0 + cd·d + cv·v, d the
  horizontal distance from the stance ankle to the centre of mass, v the centre of mass's
  horizontal velocity;
- knees and ankles relative to their parent link;
- the stance hip by τ_stance = −τ_torso − τ_swing, so that the hips together apply τ_torso to
  the trunk (a hip torque τ acts +τ on the thigh and −τ on the trunk);
- every joint torque limited to ±limit; the swing hip's is limited before the stance hip's rule
  uses it, so the stance hip compensates the swing torque actually applied.

Ablations (the chapter's ``balance_feedback``, ``world_frame``, ``stance_hip_rule``):
feedback off sets cd = cv = 0; world frame off measures the swing hip relative to the trunk
(its hip angle) and the torso relative to the stance thigh (trunk − thigh = −stance hip
angle); the stance-hip rule off drives the stance hip by a plain PD towards the hip angle that
puts the trunk at its target (thigh − tor in the world frame, −tor relative to the thigh).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .biped import LEG, Biped


@dataclass(frozen=True)
class Gains:
    kp: float = 300.0  # the paper's §7: kp = 300 N·m/rad, kd = 30 N·m·s/rad at every joint
    kd: float = 30.0
    limit: float = 1000.0
    balance_feedback: bool = True
    world_frame: bool = True
    stance_hip_rule: bool = True


def torques(biped: Biped, q: np.ndarray, qd: np.ndarray, state: np.ndarray, rows: list[dict], g: Gains) -> dict:
    """The law at a batch of B states (q, q̇: (B, 9); FSM state: (B,)): stance leg, d, v,
    targets (B, 6: torso, swing hip with feedback, swing knee, swing ankle, stance knee, stance
    ankle), τ_torso and the six joint torques (B, 6) in coordinate order (hip, knee, ankle of A,
    then of B)."""
    q, qd, state = np.atleast_2d(q), np.atleast_2d(qd), np.atleast_1d(state)
    n = len(rows)
    row = {
        key: np.array([r[key] for r in rows])[state % n]
        for key in ("cd", "cv", "tor", "swh", "swk", "swa", "stk", "sta")
    }
    st = state // n
    sw = 1 - st
    i = np.arange(len(state))
    k = biped.kinematics(q, qd)
    d = k["com"][:, 0] - k["ankle"][i, st, 0]
    v = k["com_v"][:, 0]
    cd, cv = (row["cd"], row["cv"]) if g.balance_feedback else (0.0, 0.0)
    swh = row["swh"] + cd * d + cv * v
    js, jw = np.array(LEG)[st], np.array(LEG)[sw]

    def pd(target, angle, rate):
        return g.kp * (target - angle) - g.kd * rate

    def clamp(t):
        return np.clip(t, -g.limit, g.limit)

    if g.world_frame:
        tau_torso = pd(row["tor"], q[:, 2], qd[:, 2])
        tau_swing = pd(swh, k["link"][i, sw, 0], k["link_w"][i, sw, 0])
    else:
        tau_torso = pd(row["tor"], -q[i, js], -qd[i, js])
        tau_swing = pd(swh, q[i, jw], qd[i, jw])
    tau_swing = clamp(tau_swing)
    if g.stance_hip_rule:
        tau_stance = -tau_torso - tau_swing
    else:
        target = k["link"][i, st, 0] - row["tor"] if g.world_frame else -row["tor"]
        tau_stance = pd(target, q[i, js], qd[i, js])
    tau = np.zeros((len(state), 6))
    a, b = 3 * st, 3 * sw
    tau[i, a] = clamp(tau_stance)
    tau[i, a + 1] = clamp(pd(row["stk"], q[i, js + 1], qd[i, js + 1]))
    tau[i, a + 2] = clamp(pd(row["sta"], q[i, js + 2], qd[i, js + 2]))
    tau[i, b] = tau_swing
    tau[i, b + 1] = clamp(pd(row["swk"], q[i, jw + 1], qd[i, jw + 1]))
    tau[i, b + 2] = clamp(pd(row["swa"], q[i, jw + 2], qd[i, jw + 2]))
    targets = np.stack([row["tor"], swh, row["swk"], row["swa"], row["stk"], row["sta"]], axis=-1)
    return {"stance": st, "d": d, "v": v, "targets": targets, "torso": tau_torso, "tau": tau}
