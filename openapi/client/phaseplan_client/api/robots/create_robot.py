from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem_details import ProblemDetails
from ...models.robot_create import RobotCreate
from ...models.robot_info import RobotInfo
from ...types import Response


def _get_kwargs(
    *,
    body: RobotCreate,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/robots",
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProblemDetails | RobotInfo | None:
    if response.status_code == 201:
        response_201 = RobotInfo.from_dict(response.json())

        return response_201

    if response.status_code == 400:
        response_400 = ProblemDetails.from_dict(response.json())

        return response_400

    if response.status_code == 405:
        response_405 = ProblemDetails.from_dict(response.json())

        return response_405

    if response.status_code == 409:
        response_409 = ProblemDetails.from_dict(response.json())

        return response_409

    if response.status_code == 413:
        response_413 = ProblemDetails.from_dict(response.json())

        return response_413

    if response.status_code == 422:
        response_422 = ProblemDetails.from_dict(response.json())

        return response_422

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[ProblemDetails | RobotInfo]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: RobotCreate,
) -> Response[ProblemDetails | RobotInfo]:
    """Create Robot

     Add a user robot from a DH table or URDF (validated, then stored). A name
    already taken, ignoring case (built-ins included), is 409 ``robot_exists``:
    replace a user robot with PUT /robots/{name}.

    Args:
        body (RobotCreate): POST /robots: a new user arm called ``name`` (unique ignoring case).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | RobotInfo]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    body: RobotCreate,
) -> ProblemDetails | RobotInfo | None:
    """Create Robot

     Add a user robot from a DH table or URDF (validated, then stored). A name
    already taken, ignoring case (built-ins included), is 409 ``robot_exists``:
    replace a user robot with PUT /robots/{name}.

    Args:
        body (RobotCreate): POST /robots: a new user arm called ``name`` (unique ignoring case).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | RobotInfo
    """

    return sync_detailed(
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    body: RobotCreate,
) -> Response[ProblemDetails | RobotInfo]:
    """Create Robot

     Add a user robot from a DH table or URDF (validated, then stored). A name
    already taken, ignoring case (built-ins included), is 409 ``robot_exists``:
    replace a user robot with PUT /robots/{name}.

    Args:
        body (RobotCreate): POST /robots: a new user arm called ``name`` (unique ignoring case).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | RobotInfo]
    """

    kwargs = _get_kwargs(
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    body: RobotCreate,
) -> ProblemDetails | RobotInfo | None:
    """Create Robot

     Add a user robot from a DH table or URDF (validated, then stored). A name
    already taken, ignoring case (built-ins included), is 409 ``robot_exists``:
    replace a user robot with PUT /robots/{name}.

    Args:
        body (RobotCreate): POST /robots: a new user arm called ``name`` (unique ignoring case).

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | RobotInfo
    """

    return (
        await asyncio_detailed(
            client=client,
            body=body,
        )
    ).parsed
