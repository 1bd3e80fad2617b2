from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem_details import ProblemDetails
from ...models.trajectory_method_type_0 import TrajectoryMethodType0
from ...models.trajectory_response import TrajectoryResponse
from ...types import UNSET, Response, Unset


def _get_kwargs(
    plan_id: str,
    *,
    dt: float | Unset = 0.01,
    method: None | TrajectoryMethodType0 | Unset = UNSET,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["dt"] = dt

    json_method: None | str | Unset
    if isinstance(method, Unset):
        json_method = UNSET
    elif isinstance(method, TrajectoryMethodType0):
        json_method = method.value
    else:
        json_method = method
    params["method"] = json_method

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/plans/{plan_id}/trajectory".format(
            plan_id=quote(str(plan_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProblemDetails | TrajectoryResponse | None:
    if response.status_code == 200:
        response_200 = TrajectoryResponse.from_dict(response.json())

        return response_200

    if response.status_code == 404:
        response_404 = ProblemDetails.from_dict(response.json())

        return response_404

    if response.status_code == 405:
        response_405 = ProblemDetails.from_dict(response.json())

        return response_405

    if response.status_code == 422:
        response_422 = ProblemDetails.from_dict(response.json())

        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ProblemDetails | TrajectoryResponse]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    dt: float | Unset = 0.01,
    method: None | TrajectoryMethodType0 | Unset = UNSET,
) -> Response[ProblemDetails | TrajectoryResponse]:
    """Trajectory

     Uniform samples of one method's plan (the first ok method by default), with
    ``effort`` when the plan was made with ``options.dynamics``.

    Args:
        plan_id (str):
        dt (float | Unset): sample period, s Default: 0.01.
        method (None | TrajectoryMethodType0 | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | TrajectoryResponse]
    """

    kwargs = _get_kwargs(
        plan_id=plan_id,
        dt=dt,
        method=method,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    dt: float | Unset = 0.01,
    method: None | TrajectoryMethodType0 | Unset = UNSET,
) -> ProblemDetails | TrajectoryResponse | None:
    """Trajectory

     Uniform samples of one method's plan (the first ok method by default), with
    ``effort`` when the plan was made with ``options.dynamics``.

    Args:
        plan_id (str):
        dt (float | Unset): sample period, s Default: 0.01.
        method (None | TrajectoryMethodType0 | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | TrajectoryResponse
    """

    return sync_detailed(
        plan_id=plan_id,
        client=client,
        dt=dt,
        method=method,
    ).parsed


async def asyncio_detailed(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    dt: float | Unset = 0.01,
    method: None | TrajectoryMethodType0 | Unset = UNSET,
) -> Response[ProblemDetails | TrajectoryResponse]:
    """Trajectory

     Uniform samples of one method's plan (the first ok method by default), with
    ``effort`` when the plan was made with ``options.dynamics``.

    Args:
        plan_id (str):
        dt (float | Unset): sample period, s Default: 0.01.
        method (None | TrajectoryMethodType0 | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | TrajectoryResponse]
    """

    kwargs = _get_kwargs(
        plan_id=plan_id,
        dt=dt,
        method=method,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    dt: float | Unset = 0.01,
    method: None | TrajectoryMethodType0 | Unset = UNSET,
) -> ProblemDetails | TrajectoryResponse | None:
    """Trajectory

     Uniform samples of one method's plan (the first ok method by default), with
    ``effort`` when the plan was made with ``options.dynamics``.

    Args:
        plan_id (str):
        dt (float | Unset): sample period, s Default: 0.01.
        method (None | TrajectoryMethodType0 | Unset):

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | TrajectoryResponse
    """

    return (
        await asyncio_detailed(
            plan_id=plan_id,
            client=client,
            dt=dt,
            method=method,
        )
    ).parsed
