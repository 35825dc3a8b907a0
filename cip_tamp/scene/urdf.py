"""URDF text generated from an :class:`Articulation` (the model stays the source of truth)."""

from __future__ import annotations

from xml.sax.saxutils import quoteattr

import numpy as np
import pinocchio as pin

from cip_tamp.scene.articulation import Articulation, Box, Joint, Link, Shape


def _fmt(values) -> str:
    return " ".join(f"{float(v):.9g}" for v in values)


def _origin(X: pin.SE3) -> str:
    rpy = pin.rpy.matrixToRpy(X.rotation)
    return f'<origin xyz="{_fmt(X.translation)}" rpy="{_fmt(rpy)}"/>'


def _geometry(shape: Shape) -> str:
    g = shape.geometry
    if isinstance(g, Box):
        return f'<geometry><box size="{_fmt(g.size)}"/></geometry>'
    return f'<geometry><cylinder radius="{g.radius:.9g}" length="{g.length:.9g}"/></geometry>'


def _link(link: Link) -> str:
    inertia = link.inertia()
    # URDF inertia is about the COM in the inertial frame (here aligned with the link frame).
    I = inertia.inertia
    parts = [f"<link name={quoteattr(link.name)}>",
             (f'<inertial><origin xyz="{_fmt(inertia.lever)}" rpy="0 0 0"/><mass value="{link.mass:.9g}"/>'
              f'<inertia ixx="{I[0, 0]:.9g}" ixy="{I[0, 1]:.9g}" ixz="{I[0, 2]:.9g}" iyy="{I[1, 1]:.9g}"'
              f' iyz="{I[1, 2]:.9g}" izz="{I[2, 2]:.9g}"/></inertial>')]
    for s in link.shapes:
        parts.append(f"<visual>{_origin(s.X_LS)}{_geometry(s)}"
                     f'<material name=""><color rgba="{_fmt(s.rgba)}"/></material></visual>')
        parts.append(f"<collision>{_origin(s.X_LS)}{_geometry(s)}</collision>")
    parts.append("</link>")
    return "".join(parts)


def _joint(j: Joint) -> str:
    body = [f"<joint name={quoteattr(j.name)} type={quoteattr(j.type)}>",
            f"<parent link={quoteattr(j.parent)}/><child link={quoteattr(j.child)}/>", _origin(j.X_PJ)]
    if j.type != "fixed":
        body.append(f'<axis xyz="{_fmt(np.asarray(j.axis))}"/>')
        body.append(f'<limit lower="{j.lower:.9g}" upper="{j.upper:.9g}" effort="{j.effort:.9g}"'
                    f' velocity="{j.velocity:.9g}"/>')
        body.append(f'<dynamics damping="{j.damping:.9g}" friction="{j.friction:.9g}"/>')
    body.append("</joint>")
    return "".join(body)


def to_urdf(art: Articulation) -> str:
    """The URDF of ``art``; PyBullet applies its damping but not its friction (the world does that)."""
    lines = ['<?xml version="1.0"?>', f"<robot name={quoteattr(art.name)}>"]
    lines += [_link(link) for link in art.links]
    lines += [_joint(j) for j in art.joints]
    lines.append("</robot>")
    return "\n".join(lines)
