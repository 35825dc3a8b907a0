"""The declarative scene, simulator-free: domains, articulated objects, poses and randomisation, and the
planning domain (types, predicates, grounding tests) that training and planning share."""

from cip_tamp.scene.articulation import Articulation, Box, Catch, Cylinder, Joint, Link, Part, Shape, pose
from cip_tamp.scene.cabinet import CabinetSpec, CatchSpec, DoorSpec, DrawerSpec, build_cabinet
from cip_tamp.scene.domain import (
    Domain,
    ObjectSpec,
    PoseSpec,
    Scene,
    SceneObject,
    available_domains,
    load_domain,
)
from cip_tamp.scene.handles import HandleSpec
from cip_tamp.scene.mechanisms import LeverSpec, SlideSpec, build_lever, build_slide
from cip_tamp.scene.planning_domain import (
    PlanningDomain,
    PlanningDomainError,
    PredicateTest,
    available_planning_domains,
    load_planning_domain,
)
from cip_tamp.scene.urdf import to_urdf

__all__ = [
    "Articulation",
    "Box",
    "CabinetSpec",
    "Catch",
    "CatchSpec",
    "Cylinder",
    "Domain",
    "DoorSpec",
    "DrawerSpec",
    "HandleSpec",
    "Joint",
    "LeverSpec",
    "Link",
    "ObjectSpec",
    "Part",
    "PlanningDomain",
    "PlanningDomainError",
    "PoseSpec",
    "PredicateTest",
    "Scene",
    "SceneObject",
    "Shape",
    "SlideSpec",
    "available_domains",
    "available_planning_domains",
    "build_cabinet",
    "build_lever",
    "build_slide",
    "load_domain",
    "load_planning_domain",
    "pose",
    "to_urdf",
]
