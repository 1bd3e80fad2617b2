"""Contains all the data models used in inputs/outputs"""

from .branch_in import BranchIn
from .branch_in_arm_type_0 import BranchInArmType0
from .branch_in_elbow_type_0 import BranchInElbowType0
from .branch_in_wrist_type_0 import BranchInWristType0
from .branch_out import BranchOut
from .branch_out_arm import BranchOutArm
from .branch_out_elbow_type_0 import BranchOutElbowType0
from .branch_out_wrist import BranchOutWrist
from .dh_row import DHRow
from .dh_row_type import DHRowType
from .dh_table import DHTable
from .forward_request import ForwardRequest
from .forward_response import ForwardResponse
from .hand import Hand
from .hand_frame import HandFrame
from .hand_pose import HandPose
from .health import Health
from .inverse_dynamics_request import InverseDynamicsRequest
from .inverse_dynamics_request_method import InverseDynamicsRequestMethod
from .inverse_dynamics_response import InverseDynamicsResponse
from .inverse_request import InverseRequest
from .inverse_response import InverseResponse
from .job_out import JobOut
from .job_out_error_type_0 import JobOutErrorType0
from .job_out_status import JobOutStatus
from .joint_hard import JointHard
from .joint_info import JointInfo
from .joint_info_type import JointInfoType
from .kernel_header_format import KernelHeaderFormat
from .kernel_source_format import KernelSourceFormat
from .limits_in import LimitsIn
from .method_plan import MethodPlan
from .method_plan_info import MethodPlanInfo
from .method_plan_verification_type_0 import MethodPlanVerificationType0
from .method_summary import MethodSummary
from .opcount_route_response_opcount_route import OpcountRouteResponseOpcountRoute
from .payload import Payload
from .plan_list import PlanList
from .plan_options import PlanOptions
from .plan_options_topp_path import PlanOptionsToppPath
from .plan_request import PlanRequest
from .plan_request_methods_item import PlanRequestMethodsItem
from .plan_response import PlanResponse
from .plan_response_comparison import PlanResponseComparison
from .plan_response_limits import PlanResponseLimits
from .plan_response_plans import PlanResponsePlans
from .plan_summary import PlanSummary
from .plan_summary_methods import PlanSummaryMethods
from .plot_png_kind import PlotPngKind
from .plot_png_method_type_0 import PlotPngMethodType0
from .plot_svg_kind import PlotSvgKind
from .plot_svg_method_type_0 import PlotSvgMethodType0
from .problem_details import ProblemDetails
from .problem_details_errors_item import ProblemDetailsErrorsItem
from .ready import Ready
from .ready_job_workers import ReadyJobWorkers
from .robot_create import RobotCreate
from .robot_create_locked_joints_type_0 import RobotCreateLockedJointsType0
from .robot_create_max_acceleration_type_1 import RobotCreateMaxAccelerationType1
from .robot_info import RobotInfo
from .robot_info_locked_joints import RobotInfoLockedJoints
from .robot_info_origin import RobotInfoOrigin
from .robot_spec import RobotSpec
from .robot_spec_locked_joints_type_0 import RobotSpecLockedJointsType0
from .robot_spec_max_acceleration_type_1 import RobotSpecMaxAccelerationType1
from .segment_dynamics_out import SegmentDynamicsOut
from .segment_out import SegmentOut
from .store_typical_method_type_0 import StoreTypicalMethodType0
from .torque_out import TorqueOut
from .trajectory_header import TrajectoryHeader
from .trajectory_header_effort_type_0 import TrajectoryHeaderEffortType0
from .trajectory_method_type_0 import TrajectoryMethodType0
from .trajectory_point import TrajectoryPoint
from .trajectory_response import TrajectoryResponse
from .typical_summary import TypicalSummary
from .typical_terms import TypicalTerms
from .waypoint_in import WaypointIn
from .waypoint_out import WaypointOut

__all__ = (
    "BranchIn",
    "BranchInArmType0",
    "BranchInElbowType0",
    "BranchInWristType0",
    "BranchOut",
    "BranchOutArm",
    "BranchOutElbowType0",
    "BranchOutWrist",
    "DHRow",
    "DHRowType",
    "DHTable",
    "ForwardRequest",
    "ForwardResponse",
    "Hand",
    "HandFrame",
    "HandPose",
    "Health",
    "InverseDynamicsRequest",
    "InverseDynamicsRequestMethod",
    "InverseDynamicsResponse",
    "InverseRequest",
    "InverseResponse",
    "JobOut",
    "JobOutErrorType0",
    "JobOutStatus",
    "JointHard",
    "JointInfo",
    "JointInfoType",
    "KernelHeaderFormat",
    "KernelSourceFormat",
    "LimitsIn",
    "MethodPlan",
    "MethodPlanInfo",
    "MethodPlanVerificationType0",
    "MethodSummary",
    "OpcountRouteResponseOpcountRoute",
    "Payload",
    "PlanList",
    "PlanOptions",
    "PlanOptionsToppPath",
    "PlanRequest",
    "PlanRequestMethodsItem",
    "PlanResponse",
    "PlanResponseComparison",
    "PlanResponseLimits",
    "PlanResponsePlans",
    "PlanSummary",
    "PlanSummaryMethods",
    "PlotPngKind",
    "PlotPngMethodType0",
    "PlotSvgKind",
    "PlotSvgMethodType0",
    "ProblemDetails",
    "ProblemDetailsErrorsItem",
    "Ready",
    "ReadyJobWorkers",
    "RobotCreate",
    "RobotCreateLockedJointsType0",
    "RobotCreateMaxAccelerationType1",
    "RobotInfo",
    "RobotInfoLockedJoints",
    "RobotInfoOrigin",
    "RobotSpec",
    "RobotSpecLockedJointsType0",
    "RobotSpecMaxAccelerationType1",
    "SegmentDynamicsOut",
    "SegmentOut",
    "StoreTypicalMethodType0",
    "TorqueOut",
    "TrajectoryHeader",
    "TrajectoryHeaderEffortType0",
    "TrajectoryMethodType0",
    "TrajectoryPoint",
    "TrajectoryResponse",
    "TypicalSummary",
    "TypicalTerms",
    "WaypointIn",
    "WaypointOut",
)
