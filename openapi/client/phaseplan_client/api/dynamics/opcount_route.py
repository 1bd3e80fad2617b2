from http import HTTPStatus
from typing import Any

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.opcount_route_response_opcount_route import (
    OpcountRouteResponseOpcountRoute,
)
from ...models.problem_details import ProblemDetails
from ...types import UNSET, Response, Unset


def _get_kwargs(
    *,
    robot: str | Unset = "puma560",
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    params["robot"] = robot

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "get",
        "url": "/dynamics/opcount",
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> OpcountRouteResponseOpcountRoute | ProblemDetails | None:
    if response.status_code == 200:
        response_200 = OpcountRouteResponseOpcountRoute.from_dict(response.json())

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

    if response.status_code == 503:
        response_503 = ProblemDetails.from_dict(response.json())

        return response_503

    if client.raise_on_unexpected_status:
        raise errors.UnexpectedStatus(response.status_code, response.content)
    else:
        return None


def _build_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> Response[OpcountRouteResponseOpcountRoute | ProblemDetails]:
    return Response(
        status_code=HTTPStatus(response.status_code),
        content=response.content,
        headers=response.headers,
        parsed=_parse_response(client=client, response=response),
    )


def sync_detailed(
    *,
    client: AuthenticatedClient | Client,
    robot: str | Unset = "puma560",
) -> Response[OpcountRouteResponseOpcountRoute | ProblemDetails]:
    """Opcount Route

     Operation counts of the recurrence and the Lagrange form, counted by running
    them on the counting backend (cached per robot content).

    Args:
        robot (str | Unset):  Default: 'puma560'.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[OpcountRouteResponseOpcountRoute | ProblemDetails]
    """

    kwargs = _get_kwargs(
        robot=robot,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    *,
    client: AuthenticatedClient | Client,
    robot: str | Unset = "puma560",
) -> OpcountRouteResponseOpcountRoute | ProblemDetails | None:
    """Opcount Route

     Operation counts of the recurrence and the Lagrange form, counted by running
    them on the counting backend (cached per robot content).

    Args:
        robot (str | Unset):  Default: 'puma560'.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        OpcountRouteResponseOpcountRoute | ProblemDetails
    """

    return sync_detailed(
        client=client,
        robot=robot,
    ).parsed


async def asyncio_detailed(
    *,
    client: AuthenticatedClient | Client,
    robot: str | Unset = "puma560",
) -> Response[OpcountRouteResponseOpcountRoute | ProblemDetails]:
    """Opcount Route

     Operation counts of the recurrence and the Lagrange form, counted by running
    them on the counting backend (cached per robot content).

    Args:
        robot (str | Unset):  Default: 'puma560'.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[OpcountRouteResponseOpcountRoute | ProblemDetails]
    """

    kwargs = _get_kwargs(
        robot=robot,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    *,
    client: AuthenticatedClient | Client,
    robot: str | Unset = "puma560",
) -> OpcountRouteResponseOpcountRoute | ProblemDetails | None:
    """Opcount Route

     Operation counts of the recurrence and the Lagrange form, counted by running
    them on the counting backend (cached per robot content).

    Args:
        robot (str | Unset):  Default: 'puma560'.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        OpcountRouteResponseOpcountRoute | ProblemDetails
    """

    return (
        await asyncio_detailed(
            client=client,
            robot=robot,
        )
    ).parsed
