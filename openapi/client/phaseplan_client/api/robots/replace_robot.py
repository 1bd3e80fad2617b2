from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem_details import ProblemDetails
from ...models.robot_info import RobotInfo
from ...models.robot_spec import RobotSpec
from ...types import Response


def _get_kwargs(
    name: str,
    *,
    body: RobotSpec,
) -> dict[str, Any]:
    headers: dict[str, Any] = {}

    _kwargs: dict[str, Any] = {
        "method": "put",
        "url": "/robots/{name}".format(
            name=quote(str(name), safe=""),
        ),
    }

    _kwargs["json"] = body.to_dict()

    headers["Content-Type"] = "application/json"

    _kwargs["headers"] = headers
    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProblemDetails | RobotInfo | None:
    if response.status_code == 200:
        response_200 = RobotInfo.from_dict(response.json())

        return response_200

    if response.status_code == 400:
        response_400 = ProblemDetails.from_dict(response.json())

        return response_400

    if response.status_code == 404:
        response_404 = ProblemDetails.from_dict(response.json())

        return response_404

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
    name: str,
    *,
    client: AuthenticatedClient | Client,
    body: RobotSpec,
) -> Response[ProblemDetails | RobotInfo]:
    """Replace Robot

     Replace a user robot's definition deliberately. Plans made before keep the
    old robot's content hash; later plans and jobs use the new definition.

    Args:
        name (str): the robot's name
        body (RobotSpec): A user arm: exactly one of ``dh`` (a DH table) or ``urdf`` (URDF text);
            the
            chain options apply to ``urdf`` only.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | RobotInfo]
    """

    kwargs = _get_kwargs(
        name=name,
        body=body,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    body: RobotSpec,
) -> ProblemDetails | RobotInfo | None:
    """Replace Robot

     Replace a user robot's definition deliberately. Plans made before keep the
    old robot's content hash; later plans and jobs use the new definition.

    Args:
        name (str): the robot's name
        body (RobotSpec): A user arm: exactly one of ``dh`` (a DH table) or ``urdf`` (URDF text);
            the
            chain options apply to ``urdf`` only.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | RobotInfo
    """

    return sync_detailed(
        name=name,
        client=client,
        body=body,
    ).parsed


async def asyncio_detailed(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    body: RobotSpec,
) -> Response[ProblemDetails | RobotInfo]:
    """Replace Robot

     Replace a user robot's definition deliberately. Plans made before keep the
    old robot's content hash; later plans and jobs use the new definition.

    Args:
        name (str): the robot's name
        body (RobotSpec): A user arm: exactly one of ``dh`` (a DH table) or ``urdf`` (URDF text);
            the
            chain options apply to ``urdf`` only.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | RobotInfo]
    """

    kwargs = _get_kwargs(
        name=name,
        body=body,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    name: str,
    *,
    client: AuthenticatedClient | Client,
    body: RobotSpec,
) -> ProblemDetails | RobotInfo | None:
    """Replace Robot

     Replace a user robot's definition deliberately. Plans made before keep the
    old robot's content hash; later plans and jobs use the new definition.

    Args:
        name (str): the robot's name
        body (RobotSpec): A user arm: exactly one of ``dh`` (a DH table) or ``urdf`` (URDF text);
            the
            chain options apply to ``urdf`` only.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | RobotInfo
    """

    return (
        await asyncio_detailed(
            name=name,
            client=client,
            body=body,
        )
    ).parsed
