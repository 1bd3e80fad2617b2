from http import HTTPStatus
from typing import Any
from urllib.parse import quote

import httpx

from ... import errors
from ...client import AuthenticatedClient, Client
from ...models.problem_details import ProblemDetails
from ...models.store_typical_method_type_0 import StoreTypicalMethodType0
from ...models.typical_summary import TypicalSummary
from ...types import UNSET, Response, Unset


def _get_kwargs(
    plan_id: str,
    *,
    method: None | StoreTypicalMethodType0 | Unset = UNSET,
    spacing: float | Unset = 0.02,
) -> dict[str, Any]:

    params: dict[str, Any] = {}

    json_method: None | str | Unset
    if isinstance(method, Unset):
        json_method = UNSET
    elif isinstance(method, StoreTypicalMethodType0):
        json_method = method.value
    else:
        json_method = method
    params["method"] = json_method

    params["spacing"] = spacing

    params = {k: v for k, v in params.items() if v is not UNSET and v is not None}

    _kwargs: dict[str, Any] = {
        "method": "post",
        "url": "/plans/{plan_id}/typical".format(
            plan_id=quote(str(plan_id), safe=""),
        ),
        "params": params,
    }

    return _kwargs


def _parse_response(
    *, client: AuthenticatedClient | Client, response: httpx.Response
) -> ProblemDetails | TypicalSummary | None:
    if response.status_code == 201:
        response_201 = TypicalSummary.from_dict(response.json())

        return response_201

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
) -> Response[ProblemDetails | TypicalSummary]:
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
    method: None | StoreTypicalMethodType0 | Unset = UNSET,
    spacing: float | Unset = 0.02,
) -> Response[ProblemDetails | TypicalSummary]:
    """Store Typical

     Store a plan as a typical trajectory: D, E and their partials with respect
    to q and q̇ at knots ``spacing`` s apart (replaces an earlier one).

    Args:
        plan_id (str):
        method (None | StoreTypicalMethodType0 | Unset): default: first ok
        spacing (float | Unset): s between knots Default: 0.02.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | TypicalSummary]
    """

    kwargs = _get_kwargs(
        plan_id=plan_id,
        method=method,
        spacing=spacing,
    )

    response = client.get_httpx_client().request(
        **kwargs,
    )

    return _build_response(client=client, response=response)


def sync(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    method: None | StoreTypicalMethodType0 | Unset = UNSET,
    spacing: float | Unset = 0.02,
) -> ProblemDetails | TypicalSummary | None:
    """Store Typical

     Store a plan as a typical trajectory: D, E and their partials with respect
    to q and q̇ at knots ``spacing`` s apart (replaces an earlier one).

    Args:
        plan_id (str):
        method (None | StoreTypicalMethodType0 | Unset): default: first ok
        spacing (float | Unset): s between knots Default: 0.02.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | TypicalSummary
    """

    return sync_detailed(
        plan_id=plan_id,
        client=client,
        method=method,
        spacing=spacing,
    ).parsed


async def asyncio_detailed(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    method: None | StoreTypicalMethodType0 | Unset = UNSET,
    spacing: float | Unset = 0.02,
) -> Response[ProblemDetails | TypicalSummary]:
    """Store Typical

     Store a plan as a typical trajectory: D, E and their partials with respect
    to q and q̇ at knots ``spacing`` s apart (replaces an earlier one).

    Args:
        plan_id (str):
        method (None | StoreTypicalMethodType0 | Unset): default: first ok
        spacing (float | Unset): s between knots Default: 0.02.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        Response[ProblemDetails | TypicalSummary]
    """

    kwargs = _get_kwargs(
        plan_id=plan_id,
        method=method,
        spacing=spacing,
    )

    response = await client.get_async_httpx_client().request(**kwargs)

    return _build_response(client=client, response=response)


async def asyncio(
    plan_id: str,
    *,
    client: AuthenticatedClient | Client,
    method: None | StoreTypicalMethodType0 | Unset = UNSET,
    spacing: float | Unset = 0.02,
) -> ProblemDetails | TypicalSummary | None:
    """Store Typical

     Store a plan as a typical trajectory: D, E and their partials with respect
    to q and q̇ at knots ``spacing`` s apart (replaces an earlier one).

    Args:
        plan_id (str):
        method (None | StoreTypicalMethodType0 | Unset): default: first ok
        spacing (float | Unset): s between knots Default: 0.02.

    Raises:
        errors.UnexpectedStatus: If the server returns an undocumented status code and Client.raise_on_unexpected_status is True.
        httpx.TimeoutException: If the request takes longer than Client.timeout.

    Returns:
        ProblemDetails | TypicalSummary
    """

    return (
        await asyncio_detailed(
            plan_id=plan_id,
            client=client,
            method=method,
            spacing=spacing,
        )
    ).parsed
