from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Self, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="TypicalTerms")


@_attrs_define
class TypicalTerms:
    """The stored terms at K knots: ``times`` (K,), ``q``/``qd`` (K, n), Paul's D
    as ``inertia`` (K, n, n), E as ``bias`` (K, n), ``inertia_dq`` (K, n, n, n) =
    ∂D_ij/∂q_m, ``bias_dq``/``bias_dqd`` (K, n, n) = ∂E_i/∂q_m, ∂E_i/∂q̇_m.

        Attributes:
            arm_hash (str): content hash of the arm the terms were computed for
            bias (list[list[float]]):
            bias_dq (list[list[list[float]]]):
            bias_dqd (list[list[list[float]]]):
            dof (int):
            duration (float): s, the plan's
            inertia (list[list[list[float]]]):
            inertia_dq (list[list[list[list[float]]]]):
            knots (int):
            method (str):
            plan_id (str):
            q (list[list[float]]):
            qd (list[list[float]]):
            radius_q (float): 'nearby': every joint within this, rad or m
            radius_qd (float): 'nearby': every joint within this, rad/s or m/s
            robot (str):
            spacing (float): s between knots
            times (list[float]):
            url (str):
    """

    arm_hash: str
    bias: list[list[float]]
    bias_dq: list[list[list[float]]]
    bias_dqd: list[list[list[float]]]
    dof: int
    duration: float
    inertia: list[list[list[float]]]
    inertia_dq: list[list[list[list[float]]]]
    knots: int
    method: str
    plan_id: str
    q: list[list[float]]
    qd: list[list[float]]
    radius_q: float
    radius_qd: float
    robot: str
    spacing: float
    times: list[float]
    url: str
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        arm_hash = self.arm_hash

        bias = []
        for bias_item_data in self.bias:
            bias_item = bias_item_data

            bias.append(bias_item)

        bias_dq = []
        for bias_dq_item_data in self.bias_dq:
            bias_dq_item = []
            for bias_dq_item_item_data in bias_dq_item_data:
                bias_dq_item_item = bias_dq_item_item_data

                bias_dq_item.append(bias_dq_item_item)

            bias_dq.append(bias_dq_item)

        bias_dqd = []
        for bias_dqd_item_data in self.bias_dqd:
            bias_dqd_item = []
            for bias_dqd_item_item_data in bias_dqd_item_data:
                bias_dqd_item_item = bias_dqd_item_item_data

                bias_dqd_item.append(bias_dqd_item_item)

            bias_dqd.append(bias_dqd_item)

        dof = self.dof

        duration = self.duration

        inertia = []
        for inertia_item_data in self.inertia:
            inertia_item = []
            for inertia_item_item_data in inertia_item_data:
                inertia_item_item = inertia_item_item_data

                inertia_item.append(inertia_item_item)

            inertia.append(inertia_item)

        inertia_dq = []
        for inertia_dq_item_data in self.inertia_dq:
            inertia_dq_item = []
            for inertia_dq_item_item_data in inertia_dq_item_data:
                inertia_dq_item_item = []
                for inertia_dq_item_item_item_data in inertia_dq_item_item_data:
                    inertia_dq_item_item_item = inertia_dq_item_item_item_data

                    inertia_dq_item_item.append(inertia_dq_item_item_item)

                inertia_dq_item.append(inertia_dq_item_item)

            inertia_dq.append(inertia_dq_item)

        knots = self.knots

        method = self.method

        plan_id = self.plan_id

        q = []
        for q_item_data in self.q:
            q_item = q_item_data

            q.append(q_item)

        qd = []
        for qd_item_data in self.qd:
            qd_item = qd_item_data

            qd.append(qd_item)

        radius_q = self.radius_q

        radius_qd = self.radius_qd

        robot = self.robot

        spacing = self.spacing

        times = self.times

        url = self.url

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "arm_hash": arm_hash,
                "bias": bias,
                "bias_dq": bias_dq,
                "bias_dqd": bias_dqd,
                "dof": dof,
                "duration": duration,
                "inertia": inertia,
                "inertia_dq": inertia_dq,
                "knots": knots,
                "method": method,
                "plan_id": plan_id,
                "q": q,
                "qd": qd,
                "radius_q": radius_q,
                "radius_qd": radius_qd,
                "robot": robot,
                "spacing": spacing,
                "times": times,
                "url": url,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls, src_dict: Mapping[str, Any]) -> Self:
        d = dict(src_dict)
        arm_hash = d.pop("arm_hash")

        bias = []
        _bias = d.pop("bias")
        for bias_item_data in _bias:
            bias_item = cast(list[float], bias_item_data)

            bias.append(bias_item)

        bias_dq = []
        _bias_dq = d.pop("bias_dq")
        for bias_dq_item_data in _bias_dq:
            bias_dq_item = []
            _bias_dq_item = bias_dq_item_data
            for bias_dq_item_item_data in _bias_dq_item:
                bias_dq_item_item = cast(list[float], bias_dq_item_item_data)

                bias_dq_item.append(bias_dq_item_item)

            bias_dq.append(bias_dq_item)

        bias_dqd = []
        _bias_dqd = d.pop("bias_dqd")
        for bias_dqd_item_data in _bias_dqd:
            bias_dqd_item = []
            _bias_dqd_item = bias_dqd_item_data
            for bias_dqd_item_item_data in _bias_dqd_item:
                bias_dqd_item_item = cast(list[float], bias_dqd_item_item_data)

                bias_dqd_item.append(bias_dqd_item_item)

            bias_dqd.append(bias_dqd_item)

        dof = d.pop("dof")

        duration = d.pop("duration")

        inertia = []
        _inertia = d.pop("inertia")
        for inertia_item_data in _inertia:
            inertia_item = []
            _inertia_item = inertia_item_data
            for inertia_item_item_data in _inertia_item:
                inertia_item_item = cast(list[float], inertia_item_item_data)

                inertia_item.append(inertia_item_item)

            inertia.append(inertia_item)

        inertia_dq = []
        _inertia_dq = d.pop("inertia_dq")
        for inertia_dq_item_data in _inertia_dq:
            inertia_dq_item = []
            _inertia_dq_item = inertia_dq_item_data
            for inertia_dq_item_item_data in _inertia_dq_item:
                inertia_dq_item_item = []
                _inertia_dq_item_item = inertia_dq_item_item_data
                for inertia_dq_item_item_item_data in _inertia_dq_item_item:
                    inertia_dq_item_item_item = cast(
                        list[float], inertia_dq_item_item_item_data
                    )

                    inertia_dq_item_item.append(inertia_dq_item_item_item)

                inertia_dq_item.append(inertia_dq_item_item)

            inertia_dq.append(inertia_dq_item)

        knots = d.pop("knots")

        method = d.pop("method")

        plan_id = d.pop("plan_id")

        q = []
        _q = d.pop("q")
        for q_item_data in _q:
            q_item = cast(list[float], q_item_data)

            q.append(q_item)

        qd = []
        _qd = d.pop("qd")
        for qd_item_data in _qd:
            qd_item = cast(list[float], qd_item_data)

            qd.append(qd_item)

        radius_q = d.pop("radius_q")

        radius_qd = d.pop("radius_qd")

        robot = d.pop("robot")

        spacing = d.pop("spacing")

        times = cast(list[float], d.pop("times"))

        url = d.pop("url")

        typical_terms = cls(
            arm_hash=arm_hash,
            bias=bias,
            bias_dq=bias_dq,
            bias_dqd=bias_dqd,
            dof=dof,
            duration=duration,
            inertia=inertia,
            inertia_dq=inertia_dq,
            knots=knots,
            method=method,
            plan_id=plan_id,
            q=q,
            qd=qd,
            radius_q=radius_q,
            radius_qd=radius_qd,
            robot=robot,
            spacing=spacing,
            times=times,
            url=url,
        )

        typical_terms.additional_properties = d
        return typical_terms

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
